"""Regression tests of the defects found by probing liekit as a new user and a
fuzzer would (one test, or one parametrized test, per defect; the numbers are
those of the defect list).

Each test reproduces the original failure mode and asserts the expected
behaviour. Where the fix is not complete yet the test is marked
``xfail(strict=True)`` with the exact failure as the reason, so it turns into an
error the moment the behaviour is fixed.

14 (CLI: a byte-order mark, an empty CSV field, write errors) is covered in
``tests/test_cli.py``: ``test_batch_file_with_a_byte_order_mark``,
``test_empty_csv_field_is_an_error``, ``test_empty_field_on_the_command_line``,
``test_write_error_is_one_line``, ``test_broken_pipe_is_silent`` and
``test_dev_full_as_stdout``. The 1- and 2-axis Euler sequences of 15 are in
``tests/test_euler.py``.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from liekit import SE2, SE3, SO2, SO3
from liekit.cli import main

GROUPS = [SO2, SE2, SO3, SE3]
DTYPES = [np.float64, np.float32]
IDS = [G.__name__ for G in GROUPS]


def eps(dtype) -> float:
    return float(np.finfo(dtype).eps)


def rot_dim(G) -> int:
    """The number of rotation parameters (quaternion / (cos, sin)) of ``G``."""
    return getattr(G, "_rotation", G).param_dim


def unaligned(a) -> np.ndarray:
    """A C-contiguous, writeable but unaligned copy of ``a`` (offset 1 byte in a
    buffer, as ``np.frombuffer(buf, offset=1)``)."""
    a = np.asarray(a)
    buf = bytearray(a.nbytes + 1)
    u = np.frombuffer(buf, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
    u[...] = a
    assert u.flags.c_contiguous and not u.flags.aligned and u.flags.writeable
    return u


def packed_field(a) -> np.ndarray:
    """``a`` (float64, shape (n, k)) as field ``"v"`` of a packed record array
    (a one-byte field before it): unaligned, and C-contiguous only for n = 1."""
    a = np.asarray(a)
    rec = np.zeros(a.shape[:-1], dtype=np.dtype([("pad", "u1"), ("v", a.dtype, a.shape[-1:])]))
    rec["v"] = a
    f = rec["v"]
    assert not f.flags.aligned
    return f


def same_bits(x, y) -> bool:
    x, y = np.asarray(x), np.asarray(y)
    return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


def params_of(r):
    return r.params if hasattr(r, "params") else np.asarray(r)


# ===================================================== 1. unaligned arrays


def _unaligned_cases():
    """(name, build(dtype) → (call on unaligned input, the same on an aligned copy))."""
    rng = np.random.default_rng(1)
    q = rng.standard_normal((5, 4))
    v3 = rng.standard_normal((5, 3))
    v6 = rng.standard_normal((5, 6))
    p7 = SE3.random(5, rng=2).params
    m3 = SO3.random(5, rng=3).as_matrix()
    m4 = SE3.random(5, rng=4).as_matrix()
    r = SO3.random(5, rng=5)
    x = SE3.random(5, rng=6)

    def case(fn, arr):
        return lambda dt: (lambda: fn(unaligned(arr.astype(dt))), lambda: fn(arr.astype(dt)))

    return {
        "SO3.from_quat": case(SO3.from_quat, q),
        "SO3.from_quat one": case(SO3.from_quat, q[0]),
        "SO3.from_quat scalar_first": case(lambda a: SO3.from_quat(a, scalar_first=True), q),
        "SO3()": case(SO3, q),
        "SO3.exp": case(SO3.exp, v3),
        "SO3.exp one": case(SO3.exp, v3[0]),
        "SO3.exp jacobians": case(lambda a: SO3.exp(a, jacobians=True), v3),
        "SO3.log": case(lambda a: SO3.from_quat(a).log(), q),
        "SO3.act": case(lambda a: r.astype(a.dtype).act(a), v3),
        "SO3.act one": case(lambda a: r[0].astype(a.dtype).act(a), v3[0]),
        "SO3.act jacobians": case(lambda a: r.astype(a.dtype).act(a, jacobians=True), v3),
        "SO3.compose": case(lambda a: r.astype(a.dtype) @ SO3.from_quat(a), q),
        "SO3.plus": case(lambda a: r.astype(a.dtype).plus(a), v3),
        "SO3.as_matrix": case(lambda a: SO3.from_quat(a).as_matrix(), q),
        "SO3.from_matrix": case(SO3.from_matrix, m3),
        "SO3.from_euler": case(lambda a: SO3.from_euler("xyz", a), v3),
        "SO3.from_euler ZY": case(lambda a: SO3.from_euler("ZY", a), v3[:, :2].copy()),
        "SO3.rz": case(SO3.rz, v3[:, 0].copy()),
        "SO3.from_axis_angle": case(lambda a: SO3.from_axis_angle(a, a.dtype.type(0.3)), v3),
        "SO3.hat": case(SO3.hat, v3),
        "SO3.right_jacobian": case(SO3.right_jacobian, v3),
        "SE3.from_params": case(SE3.from_params, p7),
        "SE3.from_params one": case(SE3.from_params, p7[0]),
        "SE3.exp": case(SE3.exp, v6),
        "SE3.exp one": case(SE3.exp, v6[0]),
        "SE3.log": case(lambda a: SE3.from_params(a).log(), p7),
        "SE3.act": case(lambda a: x.astype(a.dtype).act(a), v3),
        "SE3.compose": case(lambda a: x.astype(a.dtype) @ SE3.from_params(a), p7),
        "SE3.compose jacobians": case(
            lambda a: x.astype(a.dtype).compose(SE3.from_params(a), jacobians=True), p7
        ),
        "SE3.plus": case(lambda a: x.astype(a.dtype).plus(a, side="left"), v6),
        "SE3.as_matrix": case(lambda a: SE3.from_params(a).as_matrix(), p7),
        "SE3.from_matrix": case(SE3.from_matrix, m4),
        "SE3.from_translation": case(SE3.from_translation, v3),
        "SE3.ad": case(SE3.ad, v6),
        "SE3.vee": case(SE3.vee, SE3.hat(v6)),
        "SE2.exp": case(SE2.exp, v3),
        "SO2.from_params": case(SO2.from_params, q[:, :2].copy()),
    }


UNALIGNED = _unaligned_cases()


def _flatten(result):
    if isinstance(result, tuple):
        return [params_of(r) for r in result]
    return [params_of(result)]


@pytest.mark.parametrize("dtype", DTYPES, ids=["f64", "f32"])
@pytest.mark.parametrize("name", list(UNALIGNED))
def test_unaligned_input_is_copied(name, dtype):
    """Was: a ``PanicException`` (not an ``Exception``) from every kernel. Now the
    unaligned input is copied; the result has the bits of the aligned one."""
    on_unaligned, on_aligned = UNALIGNED[name](dtype)
    got, want = _flatten(on_unaligned()), _flatten(on_aligned())
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        assert g.dtype == np.dtype(dtype)
        assert same_bits(g, w)


def test_unaligned_record_field_and_memmap(tmp_path):
    """The two ways such arrays arise in practice: a packed record field and a
    memory map at an odd offset."""
    q = SO3.random(4, rng=7).params
    want = SO3.from_quat(q)
    one = packed_field(q[:1])[0]  # a single quaternion: contiguous and unaligned
    assert one.flags.c_contiguous
    assert same_bits(SO3.from_quat(one).params, want[0].params)
    assert same_bits(SO3.from_quat(packed_field(q)).params, want.params)
    path = tmp_path / "quats.bin"
    path.write_bytes(b"\x00" + q.tobytes())
    mm = np.memmap(path, dtype=np.float64, mode="r", offset=1, shape=(4, 4))
    assert mm.flags.c_contiguous and not mm.flags.aligned
    assert same_bits(SO3.from_quat(mm).params, want.params)
    assert same_bits(SO3.identity().act(mm[:, :3]), SO3.identity().act(q[:, :3].copy()))
    x = SE3.exp(mm[:, :3].repeat(2, axis=1))
    assert same_bits(x.params, SE3.exp(q[:, :3].repeat(2, axis=1)).params)
    del mm


def _unaligned_out_cases():
    r = SO3.random(3, rng=8)
    x = SE3.random(3, rng=9)
    p = np.ones((3, 3))
    return {
        "SO3.as_matrix": lambda dt: (r.astype(dt).as_matrix, (3, 3, 3)),
        "SO3.as_matrix one": lambda dt: (r[0].astype(dt).as_matrix, (3, 3)),
        "SO3.log": lambda dt: (r.astype(dt).log, (3, 3)),
        "SO3.log one": lambda dt: (r[0].astype(dt).log, (3,)),
        "SO3.as_rotvec": lambda dt: (r.astype(dt).as_rotvec, (3, 3)),
        "SO3.act": lambda dt: (lambda out: r.astype(dt).act(p.astype(dt), out=out), (3, 3)),
        "SO3.act one": lambda dt: (lambda out: r[0].astype(dt).act(p[0].astype(dt), out=out), (3,)),
        "SO3.as_euler": lambda dt: (lambda out: r.astype(dt).as_euler("xyz", out=out), (3, 3)),
        "SO3.magnitude": lambda dt: (r.astype(dt).magnitude, (3,)),
        "SE3.as_matrix": lambda dt: (x.astype(dt).as_matrix, (3, 4, 4)),
        "SE3.log": lambda dt: (x.astype(dt).log, (3, 6)),
        "SE3.act": lambda dt: (lambda out: x.astype(dt).act(p.astype(dt), out=out), (3, 3)),
        "SE2.as_matrix": lambda dt: (SE2.random(3, rng=1, dtype=dt).as_matrix, (3, 3, 3)),
        "SO2.log": lambda dt: (SO2.random(3, rng=1, dtype=dt).log, (3, 1)),
    }


UNALIGNED_OUT = _unaligned_out_cases()


@pytest.mark.parametrize("dtype", DTYPES, ids=["f64", "f32"])
@pytest.mark.parametrize("name", list(UNALIGNED_OUT))
def test_unaligned_out_is_a_value_error(name, dtype):
    """Was: a ``PanicException``. Now a ``ValueError`` saying what ``out`` must be,
    and ``out`` is left as it was; the same call with an aligned ``out`` works."""
    fn, shape = UNALIGNED_OUT[name](dtype)
    out = unaligned(np.full(shape, 7.0, dtype=dtype))
    with pytest.raises(ValueError, match="aligned"):
        fn(out=out)
    assert np.all(out == 7.0)
    good = np.empty(shape, dtype=dtype)
    assert fn(out=good) is good


# ======================================= 2. a failed output allocation


_ALLOC_SCRIPT = textwrap.dedent(
    """
    import resource, sys
    limit = 3 << 30  # every allocation beyond 3 GiB of address space fails at once
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    import numpy as np
    from liekit import SO3, SE3, SE2
    n = 1 << 20
    a = SO3.identity((n, 1), dtype=np.float32)
    b = SO3.identity((1, n), dtype=np.float32)
    x = SE2.identity((n, 1), dtype=np.float32)
    p = np.zeros((1, n, 2), dtype=np.float32)
    calls = {
        "compose": lambda: a @ b,
        "between": lambda: a.between(b),
        "minus": lambda: a.minus(b, side="left"),
        "compose jacobians": lambda: a.compose(b, jacobians=True),
        "act": lambda: x.act(p),
        "act jacobians": lambda: x.act(p, jacobians=True),
        "plus": lambda: x.plus(np.zeros((1, n, 3), dtype=np.float32)),
    }
    for name, f in calls.items():
        try:
            f()
        except (MemoryError, ValueError) as e:
            print(name, type(e).__name__, flush=True)
        except BaseException as e:
            print(name, "WRONG", type(e).__name__, str(e)[:100], flush=True)
        else:
            print(name, "WRONG no error", flush=True)
    print("maxrss_kib", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """
)


def test_failed_output_allocation_is_a_memory_error():
    """Was: ``PanicException: PyObject pointer is null`` for an accidental
    ``(2**20, 1) @ (1, 2**20)`` broadcast. Now NumPy's ``MemoryError``.

    Run in a child process whose address space is limited to 3 GiB, so every
    allocation of the 2**40-element outputs fails at once whatever the
    overcommit policy; the child's peak memory is checked to stay small."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    p = subprocess.run(
        [sys.executable, "-c", _ALLOC_SCRIPT],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    results = dict(ln.rsplit(" ", 1) for ln in lines[:-1])
    assert results == {
        "compose": "MemoryError",
        "between": "MemoryError",
        "minus": "MemoryError",
        "compose jacobians": "MemoryError",
        "act": "MemoryError",
        "act jacobians": "MemoryError",
        "plus": "MemoryError",
    }, p.stdout
    name, kib = lines[-1].split()
    assert name == "maxrss_kib" and int(kib) < 400 * 1024  # inputs: 16 MB each


def _overcommit_refuses_huge() -> bool:
    """Whether this kernel refuses a 16 TiB allocation at once (Linux overcommit
    mode 0 or 2); under mode 1 it would succeed and the kernel fill it."""
    try:
        with open("/proc/sys/vm/overcommit_memory") as f:
            return f.read().strip() in ("0", "2")
    except OSError:
        return False


@pytest.mark.skipif(not _overcommit_refuses_huge(), reason="allocations may overcommit")
def test_huge_output_error_is_catchable_in_process():
    """The same in this process, where the error must be an ``Exception`` (a
    ``PanicException`` is not): 2**20 × 2**20 float32 quaternions are 16 TiB,
    beyond any machine, so the allocation fails without touching memory."""
    n = 1 << 20
    a = SO3.identity((n, 1), dtype=np.float32)
    b = SO3.identity((1, n), dtype=np.float32)
    with pytest.raises(MemoryError):
        a @ b
    with pytest.raises(Exception) as info:  # noqa: PT011 - the point is `Exception`
        a.between(b, jacobians=True)
    assert isinstance(info.value, MemoryError)


# ======================================================= 3. from_axis_angle


def test_from_axis_angle_in_degrees():
    """Was: ``TypeError`` (the degrees conversion gave a NumPy scalar)."""
    r = SO3.from_axis_angle([0, 0, 1], 90, degrees=True)
    assert r.shape == () and r.dtype == np.float64
    np.testing.assert_allclose(r.params, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=4 * eps(float))
    batch = SO3.from_axis_angle(np.eye(3), 90, degrees=True)
    assert batch.shape == (3,)
    for i, e in enumerate((SO3.rx, SO3.ry, SO3.rz)):
        assert batch[i].isclose(e(90, degrees=True), atol=1e-15)
    many = SO3.from_axis_angle([0, 0, 1], [0, 90, 180], degrees=True)
    assert many.shape == (3,) and many[1].isclose(r, atol=1e-15)
    f32 = SO3.from_axis_angle(np.float32([0, 0, 1]), np.float32(90), degrees=True)
    assert f32.shape == () and f32.dtype == np.float32


# ==================================================== 4. float32 in SE(n)


@pytest.mark.parametrize("G", [SE2, SE3], ids=["SE2", "SE3"])
def test_se_random_and_from_translation_keep_float32(G):
    """Was: ``random(dtype=np.float32)`` and ``from_translation(float32)`` gave
    float64."""
    for shape in [(), 3, (2, 2)]:
        x = G.random(shape, rng=0, dtype=np.float32)
        assert x.dtype == np.float32 and x.translation().dtype == np.float32
        assert x.params.dtype == np.float32
    t = np.arange(3 * G.point_dim, dtype=np.float32).reshape(3, -1)
    y = G.from_translation(t)
    assert y.dtype == np.float32 and same_bits(y.translation(), t)
    assert G.from_translation(t[0]).dtype == np.float32
    assert G.from_translation(t.astype(np.float64)).dtype == np.float64


# ================================== 5. quaternion norms beyond the float max


SQRT_HALF = np.sqrt(0.5)


@pytest.mark.parametrize(
    ("dtype", "big"), [(np.float64, 1.3e308), (np.float32, 2.5e38)], ids=["f64", "f32"]
)
def test_quaternion_norm_beyond_the_float_maximum(dtype, big):
    """Was: "zero norm" (the norm overflowed to inf, 1/inf = 0). Now the
    normalized rotation, exactly ``[√½, √½, 0, 0]`` to a few eps."""
    with np.errstate(over="ignore"):
        assert not np.isfinite(np.hypot(dtype(big), dtype(big)))  # the norm does overflow
    want = np.array([SQRT_HALF, SQRT_HALF, 0, 0])
    tol = 4 * eps(dtype)
    q = np.array([big, big, 0, 0], dtype=dtype)
    for r in (SO3.from_quat(q), SO3(q), SO3.from_quat(q[None])[0]):
        assert r.dtype == dtype
        np.testing.assert_allclose(r.params, want, rtol=0, atol=tol)
    r = SO3.from_quat(np.array([0, big, big, 0], dtype=dtype), scalar_first=True)
    np.testing.assert_allclose(r.params, want, rtol=0, atol=tol)
    p = np.array([big, big, 0, 0, 1, 2, 3], dtype=dtype)
    for x in (SE3.from_params(p), SE3.from_params(p[None])[0]):
        np.testing.assert_allclose(x.params, np.r_[want, 1, 2, 3], rtol=0, atol=tol)
    z = SO2.from_params(np.array([big, big], dtype=dtype))
    np.testing.assert_allclose(z.params, want[:2], rtol=0, atol=tol)
    w = SE2.from_params(np.array([[big, -big, 1, 2]], dtype=dtype))
    np.testing.assert_allclose(w.params[0], [SQRT_HALF, -SQRT_HALF, 1, 2], rtol=0, atol=tol)


@pytest.mark.parametrize(
    ("rep", "numbers", "tail"),
    [
        ("quat", ["1.3e308", "1.3e308", "0", "0"], []),
        ("pose", ["1", "2", "3", "1.3e308", "1.3e308", "0", "0"], [1, 2, 3]),
    ],
)
def test_cli_quaternion_norm_beyond_the_float_maximum(capsys, rep, numbers, tail):
    """The CLI (``liekit convert quat ...``) said "zero norm" too."""
    to = "quat" if rep == "quat" else "pose"
    rc = main(["convert", rep, *numbers, "--to", to, "--csv"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    row = np.loadtxt(io.StringIO(out.splitlines()[1]), delimiter=",")
    if rep == "pose":  # pose rows: translation, then quaternion
        row = np.r_[row[3:], row[:3]]
    np.testing.assert_allclose(row, [SQRT_HALF, SQRT_HALF, 0, 0, *tail], rtol=0, atol=4e-16)


# ================================================ 6. mixed float64/float32


def _mixed(G, n=64):
    rng = np.random.default_rng(11)
    x64 = G.random(n, rng=rng)
    y64 = G.random(n, rng=rng)
    v64 = rng.standard_normal((n, G.dof))
    p64 = rng.standard_normal((n, G.point_dim))
    return x64, y64, v64, p64


def _mixed_ops():
    """(name, f(x, y, v, p)) for the operations with a second operand."""
    return {
        "plus": lambda x, y, v, p: x.plus(v),
        "plus left": lambda x, y, v, p: x.plus(v, side="left"),
        "plus jacobians": lambda x, y, v, p: x.plus(v, jacobians=True),
        "plus left jacobians": lambda x, y, v, p: x.plus(v, side="left", jacobians=True),
        "compose": lambda x, y, v, p: x @ y,
        "compose jacobians": lambda x, y, v, p: x.compose(y, jacobians=True),
        "between": lambda x, y, v, p: x.between(y),
        "between jacobians": lambda x, y, v, p: x.between(y, jacobians=True),
        "minus": lambda x, y, v, p: x.minus(y),
        "minus left jacobians": lambda x, y, v, p: x.minus(y, side="left", jacobians=True),
        "act": lambda x, y, v, p: x.act(p),
        "act jacobians": lambda x, y, v, p: x.act(p, jacobians=True),
    }


MIXED_OPS = _mixed_ops()

# Which operand is float32: "array" (the tangent or the points; the element is
# float64): the original defect (plus computed in float32, Jacobians returned
# float32). "other": the second element of compose/between/minus. "element": the
# element itself.
_BINARY = ("compose", "between", "minus")
_UNNORMALIZED = (
    "a float32 element promoted to float64 is cast without renormalizing "
    "(_base._coerce: a.astype(dt), not the element's astype), so its rotation part "
    "keeps a norm of 1 ± 6e-8: where that rotation scales a translation or a point the "
    "result differs from the all-float64 computation by ~1e-7 (3e8-5e8 eps: SE2 plus, "
    "compose, between, act and minus of a float32 second pose, SO2 act), elsewhere by "
    "40-600 eps (the O(δ²) left by the kernels' one-step renormalization); expected "
    "≤ 16 eps (0 with the renormalized promotion)"
)
# The float32-element cases that already agree to ≤ 16 eps (measured; every other
# "other"/"element" case is off by 40 eps to 5e8 eps): log renormalizes.
_ALREADY_EXACT = {
    ("SO2", "minus", "other"),
    ("SO2", "minus", "element"),
    ("SO2", "minus left jacobians", "other"),
    ("SO2", "minus left jacobians", "element"),
    ("SE2", "minus", "element"),
    ("SO3", "minus", "other"),
    ("SO3", "minus", "element"),
    ("SO3", "minus left jacobians", "other"),
    ("SO3", "minus left jacobians", "element"),
    ("SE3", "minus", "element"),
    ("SE3", "minus left jacobians", "other"),
    ("SE3", "minus left jacobians", "element"),
}


def _mixed_cases():
    cases = []
    for G in GROUPS:
        for name in MIXED_OPS:
            for which in ("array", "other", "element"):
                if which == "other" and not name.startswith(_BINARY):
                    continue
                marks: list = []
                case_id = f"{G.__name__}-{name}-{which}"
                cases.append(pytest.param(G, name, which, marks=marks, id=case_id))
    return cases


@pytest.mark.parametrize(("G", "name", "which"), _mixed_cases())
def test_mixed_dtypes_are_promoted_first(G, name, which):
    """Was: ``plus`` of a float64 element and a float32 tangent computed in float32
    (a float64 result of float32 accuracy); the Jacobians of mixed ``compose`` and
    ``plus`` were float32. Now every output is float64 and equals the all-float64
    computation (the float32 operand promoted first; an element with ``astype``,
    which renormalizes) to a few eps."""
    x, y, v, p = _mixed(G)
    f = MIXED_OPS[name]
    f64 = np.float64
    if which == "array":
        v, p = v.astype(np.float32), p.astype(np.float32)
        want = f(x, y, v.astype(f64), p.astype(f64))
    elif which == "other":
        y = y.astype(np.float32)
        want = f(x, y.astype(f64), v, p)
    else:
        x = x.astype(np.float32)
        want = f(x.astype(f64), y, v, p)
    got, want = _flatten(f(x, y, v, p)), _flatten(want)
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        assert g.dtype == np.float64
        err = float(np.max(np.abs(g - w) / np.maximum(1.0, np.abs(w))))
        assert err <= 16 * eps(f64), f"{err / eps(f64):.3g} eps"


# ============================================ 7. constructors from parameters


@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_class_call_builds_from_parameters(G):
    """Was: ``SE3(p)``, ``SE2(p)``, ``SO2(p)`` (and ``SE3("garbage", foo=1)``)
    built an object without parameters that failed only on first use. Now
    ``G(p)`` is ``G.from_params(p)`` (normalized, validated) for every group, and
    bad arguments raise ``TypeError`` or ``ValueError`` at construction."""
    x = G.random(3, rng=0)
    p = 2.0 * x.params
    p[..., rot_dim(G) :] = x.params[..., rot_dim(G) :]  # the rotation part scaled by 2
    y = G(p)
    assert type(y) is G and y.shape == (3,)
    assert same_bits(y.params, G.from_params(p).params)
    assert same_bits(y.log(), G.from_params(p).log())
    one = G(p[0].tolist())
    assert one.shape == () and same_bits(one.params, G.from_params(p[0]).params)
    with pytest.raises(TypeError):
        G("garbage", foo=1)
    with pytest.raises(TypeError):
        G("garbage")
    with pytest.raises(TypeError):
        G()
    with pytest.raises(ValueError, match="must have shape"):
        G(np.zeros(G.param_dim + 1))
    with pytest.raises(ValueError, match="NaN or infinite"):
        G(np.full(G.param_dim, np.nan))


# ============================================= 8. act(jacobians=True, out=)


@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_act_with_jacobians_rejects_out(G):
    """Was: ``out`` silently ignored (even of the wrong shape). Now ``ValueError``,
    and ``out`` is not written."""
    for x, pts in (
        (G.random(3, rng=0), np.ones((3, G.point_dim))),
        (G.random(rng=0), np.ones(G.point_dim)),
    ):
        for out in (np.full(pts.shape, 5.0), np.full((7,), 5.0)):
            with pytest.raises(ValueError, match="out"):
                x.act(pts, jacobians=True, out=out)
            assert np.all(out == 5.0)
        # without out= it still works
        y, jx, jp = x.act(pts, jacobians=True)
        assert same_bits(y, x.act(pts))


# ========================================================= 9. big-endian


@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_big_endian_float32_stays_float32(G):
    """Was: ``'>f4'`` input became float64. Now float32 (native order), with the
    bits of the native-order input."""
    rng = np.random.default_rng(3)
    x = G.random(4, rng=rng, dtype=np.float32)
    v = rng.standard_normal((4, G.dof)).astype(np.float32)
    p = rng.standard_normal((4, G.point_dim)).astype(np.float32)
    big = lambda a: a.astype(">f4")  # noqa: E731
    assert big(v).dtype.byteorder == ">"
    pairs = [
        (G.from_params(big(x.params)), G.from_params(x.params)),
        (G(big(x.params)), G(x.params)),
        (G.exp(big(v)), G.exp(v)),
        (G.exp(big(v[0])), G.exp(v[0])),
        (x.plus(big(v)), x.plus(v)),
        (x.act(big(p)), x.act(p)),
        (x[0].act(big(p[0])), x[0].act(p[0])),
        (G.from_matrix(big(x.as_matrix())), G.from_matrix(x.as_matrix())),
        (G.hat(big(v)), G.hat(v)),
        (G.right_jacobian(big(v)), G.right_jacobian(v)),
        (G.identity(dtype=">f4"), G.identity(dtype=np.float32)),
        (G.random(2, rng=1, dtype=">f4"), G.random(2, rng=1, dtype=np.float32)),
    ]
    if G in (SE2, SE3):
        pairs.append((G.from_translation(big(p)), G.from_translation(p)))
    if G is SO3:
        pairs.append((SO3.from_quat(big(x.params)), SO3.from_quat(x.params)))
        pairs.append((SO3.from_euler("xyz", big(v)), SO3.from_euler("xyz", v)))
    for got, want in pairs:
        g, w = params_of(got), params_of(want)
        assert g.dtype == np.float32 and g.dtype.isnative
        assert same_bits(g, w)


# ======================================== 10. renormalizing across dtypes


def _max_norm_error(x) -> float:
    k = rot_dim(type(x))
    return float(np.max(np.abs(np.linalg.norm(x.params[..., :k], axis=-1) - 1.0)))


@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_mixed_dtype_storage_renormalizes(G):
    """Was: ``concatenate``, item assignment and ``from_rotation_translation`` of
    float32 into float64 kept the float32 rotation parts (norms 1 ± 1.2e-7). Now
    the norms are 1 to float64 rounding."""
    tol = 4 * eps(np.float64)
    a64 = G.random(50, rng=0)
    b32 = G.random(50, rng=1, dtype=np.float32)
    assert _max_norm_error(b32.astype(np.float64)) <= tol
    c = G.concatenate([a64, b32])
    assert c.dtype == np.float64 and _max_norm_error(c) <= tol
    c = G.concatenate([b32, b32.astype(np.float64)])
    assert c.dtype == np.float64 and _max_norm_error(c) <= tol
    y = G.random(50, rng=2)
    y[:] = b32
    assert y.dtype == np.float64 and _max_norm_error(y) <= tol
    y = G.random(50, rng=2)
    for i in range(50):
        y[i] = b32[i]
    assert _max_norm_error(y) <= tol
    if G in (SE2, SE3):
        r32 = G._rotation.random(50, rng=3, dtype=np.float32)
        z = G.from_rotation_translation(r32, np.ones((50, G.point_dim)))
        assert z.dtype == np.float64 and _max_norm_error(z) <= tol


@pytest.mark.parametrize("G", [SE2, SE3], ids=["SE2", "SE3"])
def test_overflowing_cast_on_item_assignment_raises(G):
    """Was: a float64 pose with translation 1e300 assigned into a float32 batch
    stored ``inf`` (``log()`` then NaN). Now ``ValueError``; the batch is unchanged."""
    y = G.identity(3, dtype=np.float32)
    before = y.params.copy()
    big = G.from_translation(np.r_[1e300, np.zeros(G.point_dim - 1)])
    with pytest.raises(ValueError, match="NaN or infinite"):
        y[1] = big
    with pytest.raises(ValueError, match="NaN or infinite"):
        y[:] = big
    assert same_bits(y.params, before) and not np.any(np.isnan(y.log()))
    with pytest.raises(ValueError):
        big.astype(np.float32)
    with pytest.raises(ValueError):
        G.concatenate([G.identity(2, dtype=np.float32), big.reshape(1)]).astype(np.float32)


# ========================================= 11. no NaN at extreme magnitudes


def _extreme_pairs(G):
    n = G.point_dim
    e0 = np.r_[1.0, np.zeros(n - 1)]
    a = G.from_translation(9e307 * e0)
    b = G.from_translation(-9e307 * e0)
    rot = G._rotation.exp(np.full(G._rotation.dof, 0.4))
    c = G.from_rotation_translation(rot, np.full(n, 9e307))
    d = G.from_rotation_translation(rot.inverse(), np.full(n, -9e307))
    return [(a, b), (b, a), (c, d), (a, d)]


def _no_nan(r) -> bool:
    return not any(np.any(np.isnan(x)) for x in _flatten(r))


_MINUS_NAN = (
    "the core's minus is Log of the overflowed difference: SE2 minus of translations "
    "[9e307, 0] and [-9e307, 0] gives [inf, nan, 0] (expected [inf, 0, 0]); SE3 gives "
    "[nan, nan, nan, 0, 0, 0] (expected [inf, 0, 0, 0, 0, 0]); log's V⁻¹ t multiplies "
    "the infinite translation by 0 (both sides, with and without jacobians)"
)


@pytest.mark.parametrize("G", [SE2, SE3], ids=["SE2", "SE3"])
def test_between_at_extreme_magnitudes_is_not_nan(G):
    """Was: NaN from the fused ``between`` of poses at ±9e307. Now ±inf where the
    exact difference overflows, the rest correct."""
    with np.errstate(over="ignore", invalid="ignore"):
        for a, b in _extreme_pairs(G):
            for r in (a.between(b), a.reshape(1).between(b), a.between(b, jacobians=True)[0]):
                assert _no_nan(r), (a, b, r)
        a, b = _extreme_pairs(G)[0]
        z = a.between(b)
        assert same_bits(z.rotation().params, G._rotation.identity().params)
        t = z.translation()
        assert t[0] == -np.inf and np.all(t[1:] == 0)


_BETWEEN_JAC_NAN = (
    "between(jacobians=True) of SE2 translations [9e307, 0] and [-9e307, 0]: the pose is "
    "[1, 0, -inf, 0] (correct) but J_x = -Ad(Z⁻¹) has NaN: SE2 [[-1, -0, nan], "
    "[0, -1, inf], [-0, -0, -1]] (expected [[-1, 0, 0], [0, -1, inf], [0, 0, -1]]), SE3 "
    "NaN in row 0, columns 3-5; the inverse of the overflowed pose computes Rᵀ t with "
    "0 · inf"
)


@pytest.mark.parametrize(
    "G",
    [
        SE2,
        pytest.param(
            SE3,
            marks=pytest.mark.xfail(
                strict=True,
                reason="SE3 poses at ±9e307 on every axis: between gives the translation "
                "[-inf, -inf, -inf]; the [t]x R block of -Ad(Z⁻¹) is then inf - inf, "
                "undefined (documented in docs/errors.md)",
            ),
        ),
    ],
    ids=["SE2", "SE3"],
)
def test_between_jacobians_at_extreme_magnitudes_are_not_nan(G):
    """The Jacobians of the same ``between``: inf where the exact entry
    overflows, never NaN (docs/errors.md)."""
    with np.errstate(over="ignore", invalid="ignore"):
        for a, b in _extreme_pairs(G):
            assert _no_nan(a.between(b, jacobians=True)), (a, b)


@pytest.mark.parametrize("side", ["right", "left"])
@pytest.mark.parametrize("G", [SE2, SE3], ids=["SE2", "SE3"])
def test_minus_at_extreme_magnitudes_is_not_nan(G, side):
    """Was: NaN from the fused ``minus`` (both sides) of poses at ±9e307. Expected:
    no NaN, inf where the exact value overflows."""
    with np.errstate(over="ignore", invalid="ignore"):
        a, b = _extreme_pairs(G)[0]
        w = a.minus(b, side=side)
        want = np.zeros(G.dof)
        want[0] = np.inf
        assert same_bits(w, want), w
        for a, b in _extreme_pairs(G):
            r = a.minus(b, side=side)
            assert _no_nan(r), (a, b, r)
            # (its Jacobians at an infinite tangent are not defined: J_r⁻¹(τ)
            # multiplies the infinite ρ by exact zeros and differences of
            # infinities; docs/errors.md lists this exception)


def test_se2_right_jacobian_inv_at_extreme_angle_is_not_nan():
    """Was: NaN from ``SE2.right_jacobian_inv([0, 0, 1.7e308])``."""
    with np.errstate(over="ignore", invalid="ignore"):
        for f in (SE2.right_jacobian_inv, SE2.left_jacobian_inv):
            for v in ([0, 0, 1.7e308], [0, 0, -1.7e308], [1e308, -1e308, 1.7e308]):
                assert not np.any(np.isnan(f(v))), (f, v)
                assert not np.any(np.isnan(f([v])))
            j = f(np.float32([0, 0, 3.4e38]))
            assert j.dtype == np.float32 and not np.any(np.isnan(j))
            assert not np.any(np.isnan(SE3.right_jacobian_inv([0, 0, 0, 0, 0, 1.7e308])))


# =========================================== 12. one rule for tangents


TANGENT_FUNCTIONS = [
    "hat",
    "exp",
    "ad",
    "right_jacobian",
    "left_jacobian",
    "right_jacobian_inv",
    "left_jacobian_inv",
    "plus",
    "plus left",
    "plus jacobians",
    "exp jacobians",
    "vee",
]


class _AsList:
    """``v`` passed on as a nested list (``shape`` kept for building the element)."""

    def __init__(self, v):
        self.shape, self.list = v.shape, v.tolist()


def _call_tangent(G, name, v):
    if name == "vee":
        m = np.zeros(v.shape[:-1] + (G.matrix_dim, G.matrix_dim), dtype=v.dtype)
        m[..., 1, 0] = v[..., -1]  # an algebra entry every group reads
        return G.vee(m)
    if isinstance(v, _AsList):
        shape, v = v.shape, v.list
    else:
        shape = v.shape
    if name.startswith("plus"):
        x = G.identity(shape[:-1])
        return x.plus(v, side="left" if "left" in name else "right", jacobians="jac" in name)
    if name == "exp jacobians":
        return G.exp(v, jacobians=True)
    return getattr(G, name)(v)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize("name", TANGENT_FUNCTIONS)
@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_every_tangent_function_rejects_non_finite_input(G, name, bad):
    """Was: ``hat``, ``vee`` (and ``exp``) accepted NaN while ``ad`` and the
    Jacobians rejected it. Now one rule: ``ValueError`` naming the index, for a
    batch, a single vector and a list."""
    v = np.zeros((3, G.dof))
    v[1, -1] = bad
    with pytest.raises(ValueError, match=r"at index \(1,\) has a NaN or infinite entry"):
        _call_tangent(G, name, v)
    with pytest.raises(ValueError, match=r"at index \(1,\) has a NaN or infinite entry"):
        _call_tangent(G, name, v.astype(np.float32))
    with pytest.raises(ValueError, match=r"[^)] has a NaN or infinite entry"):
        _call_tangent(G, name, v[1])
    if name != "vee":  # a nested list, converted by the fallback
        with pytest.raises(ValueError, match=r"at index \(1,\) has a NaN or infinite entry"):
            _call_tangent(G, name, _AsList(v))
    _call_tangent(G, name, np.zeros((3, G.dof)))  # finite input works


# ===================================== 13. no chained TypeErrors on lists


nan = np.nan
_FROM_QUAT_CHAINED = (
    "SO3.from_quat([[0, 0, 0, 0]]) raises the right ValueError ('quaternion at index (0,) "
    "has zero norm') but with __context__ = TypeError('quaternions must be a float32 or "
    "float64 ndarray'): _so3.SO3.from_quat calls call(_from_quat, ...) inside its "
    "'except TypeError:' block"
)
_FROM_ANGLE_CHAINED = (
    "SO2.from_angle([nan]) raises ValueError('angle at index (0,) has a NaN or infinite "
    "entry') with __context__ = the kernel's ValueError('tangent vector at index (0,) ...'): "
    "_so2.SO2.from_angle rewrites the message with 'raise ... from None' inside 'except "
    "ValueError', which hides the context in tracebacks (__suppress_context__) but still "
    "sets __context__"
)
_XY_THETA_CHAINED = (
    "SE2.from_xy_theta([0, nan], ...) raises ValueError('x at index (1,) has a NaN or "
    "infinite entry') from check_finite inside _se2's 'except ValueError as e:' block, so "
    "its __context__ is from_params's ValueError('parameter at index (1,) ...') and the "
    "traceback shows 'During handling of the above exception'"
)
CHAINED = {
    "SO3.from_quat": (lambda: SO3.from_quat([[0, 0, 0, 0]]), None),
    "SO3()": (lambda: SO3([[0, 0, 0, 0]]), None),
    "SO3.from_quat one": (lambda: SO3.from_quat([0, 0, 0, 0]), None),
    "SO3.from_quat scalar_first": (lambda: SO3.from_quat([[0, 0, 0, 0]], scalar_first=True), None),
    "SE3.exp": (lambda: SE3.exp([[nan] * 6]), None),
    "SE3.exp one": (lambda: SE3.exp([nan] * 6), None),
    "SO3.act": (lambda: SO3.identity().act([[1, 2]]), None),
    "SO3.act batch": (lambda: SO3.identity(2).act([[1, 2]]), None),
    "SE3.act jacobians": (lambda: SE3.identity().act([[1, 2]], jacobians=True), None),
    "SO3.plus": (lambda: SO3.identity(2).plus([[nan, 0, 0]]), None),
    "SE2.plus jacobians": (lambda: SE2.identity().plus([nan, 0, 0], jacobians=True), None),
    "SO3.from_matrix": (lambda: SO3.from_matrix([[[1, 0, 0], [0, 1, 0], [0, 0, -1]]]), None),
    "SE3.from_params": (lambda: SE3.from_params([[0, 0, 0, 0, 1, 2, 3]]), None),
    "SE3()": (lambda: SE3([[0, 0, 0, 0, 1, 2, 3]]), None),
    "SE2.from_params": (lambda: SE2.from_params([[0, 0, 1, 2]]), None),
    "SO2.from_angle": (lambda: SO2.from_angle([nan]), None),
    "SO2.from_angle one": (lambda: SO2.from_angle(nan), None),
    "SE2.from_xy_theta": (lambda: SE2.from_xy_theta([0, nan], [0, 0], [0, 0]), None),
    "SO3.from_euler short": (lambda: SO3.from_euler("zy", [[0, nan]]), None),
    "SO3.from_euler bad seq": (lambda: SO3.from_euler("xyzx", [[0, 0, 0, 0]]), None),
    "SO3.from_rotvec degrees": (lambda: SO3.from_rotvec([[nan, 0, 0]], degrees=True), None),
    "SE3.from_matrix": (lambda: SE3.from_matrix([np.eye(3).tolist()]), None),
    "SE3.from_rotation_translation": (
        lambda: SE3.from_rotation_translation(SO3.identity(), [[0, nan, 0]]),
        None,
    ),
    "SO3.from_euler": (lambda: SO3.from_euler("xyz", [[0, nan, 0]]), None),
    "SO3.rx": (lambda: SO3.rx([nan]), None),
    "SO3.right_jacobian": (lambda: SO3.right_jacobian([[nan, 0, 0]]), None),
    "SE3.ad": (lambda: SE3.ad([[nan] * 6]), None),
    "SO3.hat": (lambda: SO3.hat([[nan, 0, 0]]), None),
    "SE2.vee": (lambda: SE2.vee([[[0, 0, 0], [nan, 0, 0], [0, 0, 0]]]), None),
    "SE3.from_translation": (lambda: SE3.from_translation([[nan, 0, 0]]), None),
    "SO3.from_axis_angle": (lambda: SO3.from_axis_angle([[0, 0, 0]], [1]), None),
}


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(k, marks=[pytest.mark.xfail(strict=True, reason=r)] if r else [])
        for k, (_, r) in CHAINED.items()
    ],
)
def test_errors_on_list_input_are_not_chained(name):
    """Was: every error on list input came "during handling of" two ``TypeError``s
    (the core refusing the list) before the real ``ValueError``."""
    with pytest.raises(ValueError) as info:
        CHAINED[name][0]()
    assert info.value.__context__ is None, repr(info.value.__context__)
    assert info.value.__cause__ is None


# ========================================== 15. '*' and '@' say what to use


@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_star_and_matmul_with_arrays_say_what_to_use(G):
    """Was: bare ``TypeError``s ("unsupported operand type(s)"). Now the message
    says that ``@`` composes and ``.act(points)`` transforms points."""
    r = G.random(2, rng=0)
    pts = np.ones((2, G.point_dim))
    for f in (lambda: r * r, lambda: r * 2, lambda: 2 * r, lambda: r[0] * r[1]):
        with pytest.raises(TypeError) as info:
            f()
        msg = str(info.value)
        assert "'*'" in msg and "@" in msg and ".act(points)" in msg, msg
    for f in (lambda: r @ pts, lambda: r[0] @ pts[0], lambda: r @ pts.tolist(), lambda: pts @ r):
        with pytest.raises(TypeError) as info:
            f()
        msg = str(info.value)
        assert "@" in msg and "composes" in msg and ".act(points)" in msg, msg
    assert same_bits((r @ r).params, r.compose(r).params)  # '@' still composes


# ======================================= single element ≡ batch of one


N_SAMPLES = 200


def _samples(G, dtype):
    """``N_SAMPLES`` elements, tangents and points over many magnitudes (tiny and
    near-π angles included, which take the series and near-π branches)."""
    rng = np.random.default_rng([GROUPS.index(G), DTYPES.index(dtype)])
    scales = np.array([1e-9, 1e-4, 0.1, 1.0, 3.0, 3.14159])[rng.integers(0, 6, N_SAMPLES)]
    va = rng.standard_normal((N_SAMPLES, G.dof)) * scales[:, None]
    vb = rng.standard_normal((N_SAMPLES, G.dof))
    tau = (rng.standard_normal((N_SAMPLES, G.dof)) * scales[::-1, None]).astype(dtype)
    pts = (rng.standard_normal((N_SAMPLES, G.point_dim)) * 10).astype(dtype)
    return G.exp(va.astype(dtype)), G.exp(vb.astype(dtype)), tau, pts


def _ops():
    ops = {
        "compose": lambda a, b, t: a.compose(b),
        "matmul": lambda a, b, t: a @ b,
        "between": lambda a, b, t: a.between(b),
        "minus right": lambda a, b, t: a.minus(b),
        "minus left": lambda a, b, t: a.minus(b, side="left"),
        "plus right": lambda a, b, t: a.plus(t),
        "plus left": lambda a, b, t: a.plus(t, side="left"),
        "inverse": lambda a, b, t: a.inverse(),
        "log": lambda a, b, t: a.log(),
        "as_matrix": lambda a, b, t: a.as_matrix(),
        "adjoint": lambda a, b, t: a.adjoint(),
    }
    jac = {
        "compose": lambda a, b, t: a.compose(b, jacobians=True),
        "between": lambda a, b, t: a.between(b, jacobians=True),
        "minus right": lambda a, b, t: a.minus(b, jacobians=True),
        "minus left": lambda a, b, t: a.minus(b, side="left", jacobians=True),
        "plus right": lambda a, b, t: a.plus(t, jacobians=True),
        "plus left": lambda a, b, t: a.plus(t, side="left", jacobians=True),
        "inverse": lambda a, b, t: a.inverse(jacobians=True),
        "log": lambda a, b, t: a.log(jacobians=True),
    }
    ops.update({f"{k} jacobians": f for k, f in jac.items()})
    return ops


OPS = _ops()


def _assert_one_is_batch_of_one(one, batch, what):
    got = _flatten(one)
    want = [w[0] for w in _flatten(batch)]
    assert len(got) == len(want), what
    for k, (g, w) in enumerate(zip(got, want, strict=True)):
        assert same_bits(g, w), f"{what}, output {k}: {g!r} vs {w!r}"


@pytest.mark.parametrize("dtype", DTYPES, ids=["f64", "f32"])
@pytest.mark.parametrize("op", list(OPS))
@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_single_element_has_the_bits_of_a_batch_of_one(G, op, dtype):
    """``a.op(b)`` (the compiled one-element path) has the same bits as
    ``a.reshape(1).op(b.reshape(1))[0]`` (the batch kernels), outputs and
    Jacobians alike."""
    A, B, T, _ = _samples(G, dtype)
    f = OPS[op]
    for i in range(N_SAMPLES):
        a, b, t = A[i], B[i], T[i]
        a1 = G.from_params(a.params)  # an inline element (no array behind it)
        for x in (a, a1):
            _assert_one_is_batch_of_one(
                f(x, b, t), f(x.reshape(1), b.reshape(1), t[None]), f"{op} sample {i}"
            )


@pytest.mark.parametrize("dtype", DTYPES, ids=["f64", "f32"])
@pytest.mark.parametrize("jacobians", [False, True], ids=["", "jacobians"])
@pytest.mark.parametrize("G", GROUPS, ids=IDS)
def test_exp_and_act_single_match_batches(G, jacobians, dtype):
    """``exp`` and ``act`` likewise; and one element acting on many points gives,
    for each point, the bits of that point alone."""
    A, _, T, P = _samples(G, dtype)
    for i in range(N_SAMPLES):
        _assert_one_is_batch_of_one(
            G.exp(T[i], jacobians=jacobians), G.exp(T[i][None], jacobians=jacobians), f"exp {i}"
        )
        _assert_one_is_batch_of_one(
            A[i].act(P[i], jacobians=jacobians),
            A[i].reshape(1).act(P[i][None], jacobians=jacobians),
            f"act {i}",
        )
    a = A[0]
    many = _flatten(a.act(P, jacobians=jacobians))
    for j in range(N_SAMPLES):
        alone = _flatten(a.act(P[j], jacobians=jacobians))
        for k, (m, s) in enumerate(zip(many, alone, strict=True)):
            assert same_bits(m[j], s), f"act of point {j} among many, output {k}"
