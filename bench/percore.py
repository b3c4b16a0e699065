"""Per-core benchmark: every operation of ``bench/run.py`` on one thread, beside a floor.

Run:  python3 bench/percore.py   (about 18 min on a 2-core machine; ``--quick``:
      N = 1e3 only, short budget, one round; ``--no-write``: leave
      docs/percore.md alone)

Every operation of ``bench/run.py``'s ``make_cases`` (group operations and
geometry rows) at N = 1e3 and 1e6, liekit and every peer pinned to one thread
(BLAS, OpenMP, MKL and XLA through their environment variables, set before
NumPy is imported; liekit through ``set_num_threads(1)``), float64 and float32
(float32: liekit only). Beside liekit's time:

* the best peer (scipy, numpy-quaternion or the plain NumPy formula) and
  peer / liekit;
* for the Euler angles, an **accuracy-matched floor** (the plain floor plus
  what keeps liekit's error bound: double-word arguments, double evaluation of
  float32) and the floors' measured errors against mpmath (``tests/liekit_ref``,
  mpmath from the ``bench`` or ``test`` extras; without it that table says so);
* a **floor**: a plain fused C loop of the same formula (``bench/floors.c``,
  compiled now with ``cc -O3 -march=native -ffast-math``, sin / cos / atan2
  blocked so they vectorize through libmvec), writing a new array as liekit
  does, and liekit / floor. Each floor is checked against liekit's output on
  the same input before it is timed (max abs difference ≤ 1e-12 float64,
  1e-5 float32; quaternions up to sign); a floor that fails is not timed;
* for the memory-bound operations (``run.TRAFFIC``), at N = 1e6, the
  copy-bandwidth floor (bytes read + written at the copy bandwidth measured
  now) and liekit / that floor;
* liekit's float64 / float32 time.

No C compiler: the floor columns stay empty (the reason is printed). Timings are
never asserted; the machine is shared, so read the ratios.
"""

from __future__ import annotations

import os

# one thread everywhere, before NumPy / SciPy (and any BLAS) are loaded
THREAD_ENV = {
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "XLA_FLAGS": "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1",
}
os.environ.update(THREAD_ENV)

import argparse  # noqa: E402
import ctypes  # noqa: E402
import importlib.util  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import liekit  # noqa: E402
from liekit import SE3, SO3  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
CFLAGS = ["-O3", "-march=native", "-ffast-math", "-fPIC", "-shared"]
PEERS = ["scipy", "numpy-quaternion", "numpy"]  # liekit.scipy is liekit itself
TOL = {np.float64: 1e-12, np.float32: 1e-5}
SIZES = [1000, 1_000_000]
ROUNDS = 3  # turns each row's callables take (timed_together)


def _load_run():
    """``bench/run.py``, loaded by path (as it loads ``bench/geometry.py``)."""
    spec = importlib.util.spec_from_file_location("bench_run", HERE / "run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


run = _load_run()


# ------------------------------------------------------------- the floors


def compile_floors(tmp: Path):
    """``(library, None)`` with the kernels of ``bench/floors.c`` compiled into
    a shared library in ``tmp``, or ``(None, why)``."""
    cc = next(
        (c for c in (os.environ.get("CC"), "cc", "gcc", "clang") if c and shutil.which(c)), None
    )
    if cc is None:
        return None, "no C compiler found (cc, gcc, clang; or $CC)"
    so = tmp / "floors.so"
    cmd = [cc, *CFLAGS, str(HERE / "floors.c"), "-o", str(so), "-lm"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.SubprocessError) as exc:
        return None, f"{' '.join(cmd)} failed: {exc}"
    if r.returncode != 0:
        return None, f"{' '.join(cmd)} failed:\n{r.stderr.strip()}"
    try:
        lib = ctypes.CDLL(str(so))
    except OSError as exc:
        return None, f"loading {so} failed: {exc}"
    return lib, " ".join([Path(cc).name, *CFLAGS, "bench/floors.c", "-lm"])


def vector_math(lib_path: Path) -> str:
    """The libmvec vector variants the floors' library calls (``nm -D``)."""
    nm = shutil.which("nm")
    if nm is None:
        return "nm not found: vector variants not checked"
    try:
        out = subprocess.run([nm, "-D", str(lib_path)], capture_output=True, text=True).stdout
    except OSError:
        return "nm failed: vector variants not checked"
    names = sorted({ln.split()[-1].split("@")[0] for ln in out.splitlines() if "_ZGV" in ln})
    return ", ".join(names) if names else "none (scalar sin / cos / atan2 only)"


# (floor kernel, output shape per element, inputs from run.group_inputs,
#  whether the output holds quaternions to compare up to sign: None, or the
#  slice of each element's row that is a quaternion)
FLOORS = {
    "SO3 exp": ("so3_exp", (4,), ["v"], slice(0, 4)),
    "SO3 log": ("so3_log", (3,), ["a"], None),
    "SO3 compose": ("compose", (4,), ["a", "b"], slice(0, 4)),
    "SO3 inverse": ("inverse", (4,), ["a"], slice(0, 4)),
    "SO3 act N×N": ("actnn", (3,), ["a", "p"], None),
    "SO3 act 1×N": ("act1n", (3,), ["a1", "p"], None),
    "from_quat+as_matrix": ("quat_matrix", (3, 3), ["q"], None),
    "SO3 from_matrix": ("from_matrix", (4,), ["m"], slice(0, 4)),
    "SO3 from_euler": ("from_euler_xyz", (4,), ["e"], slice(0, 4)),
    "SO3 as_euler": ("as_euler_xyz", (3,), ["a"], None),
    "SE3 exp": ("se3_exp", (7,), ["tau"], slice(0, 4)),
    "SE3 log": ("se3_log", (6,), ["ta"], None),
    "SE3 compose": ("se3_compose", (7,), ["ta", "tb"], slice(0, 4)),
    "SE3 act": ("se3_act", (3,), ["ta", "p"], None),
    "SO3 right_jacobian": ("right_jacobian", (3, 3), ["v"], None),
}


# accuracy-matched floors (bench/floors.c): the plain floor plus exactly what
# keeps liekit's Euler angles accurate (double-word arguments in float64, the
# float32 formulas in double); {op: {dtype: kernel}}
MATCHED = {
    "SO3 as_euler": {np.float64: "as_euler_xyz_dw_f64", np.float32: "as_euler_xyz_dw_f32"},
    "SO3 from_euler": {np.float32: "from_euler_xyz_dw_f32"},
}


def _array(x, dt):
    """The float buffer of a liekit object (its params) or of an array."""
    x = getattr(x, "params", x)
    return np.ascontiguousarray(np.asarray(x), dtype=dt)


def floor_call(lib, op: str, inputs: dict, n: int, dt, matched: bool = False):
    """A zero-argument callable running the C floor of ``op`` (its
    accuracy-matched floor, ``MATCHED``, if ``matched``) on the same inputs as
    liekit's row, allocating its output (``np.empty``) inside."""
    kernel, shape, names, _ = FLOORS[op]
    sfx = "_f64" if dt == np.float64 else "_f32"
    fn = getattr(lib, MATCHED[op][dt] if matched else kernel + sfx)
    fn.restype = None
    fn.argtypes = [ctypes.c_void_p] * (len(names) + 1) + [ctypes.c_long]
    bufs = [_array(inputs[k], dt) for k in names]
    ptrs = [b.ctypes.data for b in bufs]
    out_shape = (n, *shape)

    def call():
        out = np.empty(out_shape, dt)
        fn(*ptrs, out.ctypes.data, n)
        return out

    call.keep = bufs  # the inputs outlive the callable's pointers
    return call


def floor_error(op: str, floor_out, liekit_out, dt) -> float:
    """Max abs difference of the floor's output from liekit's (quaternion
    parts up to sign)."""
    f = np.asarray(floor_out, dtype=np.float64).reshape(len(floor_out), -1)
    ref = _array(liekit_out, np.float64).reshape(len(floor_out), -1)
    qs = FLOORS[op][3]
    if qs is not None:
        dot = np.sum(f[:, qs] * ref[:, qs], axis=1)
        f = f.copy()
        f[dot < 0, qs] *= -1
    return float(np.max(np.abs(f - ref)))


def edge_inputs(dt) -> dict:
    """Rotation vectors where the formulas branch: tiny (the Taylor series,
    1e-12 … 1e-3 rad, around float32's and float64's thresholds) and near π
    (w ≈ 0), with tangents, rotations and transforms built from them; for a
    second accuracy check of the angle-based floors."""
    rng = np.random.default_rng(5)
    u = rng.normal(size=(600, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    ang = np.concatenate(
        [10.0 ** rng.uniform(-12, -3, 300), np.pi - 10.0 ** rng.uniform(-9, -1, 300)]
    )
    v = (u * ang[:, None]).astype(dt)
    tau = np.concatenate([rng.normal(size=(600, 3)), v], axis=1).astype(dt)
    return {"v": v, "a": SO3.exp(v), "tau": tau, "ta": SE3.exp(tau)}


EDGE_OPS = {
    "SO3 exp": lambda g: SO3.exp(g["v"]),
    "SO3 log": lambda g: g["a"].log(),
    "SE3 exp": lambda g: SE3.exp(g["tau"]),
    "SE3 log": lambda g: g["ta"].log(),
    "SO3 right_jacobian": lambda g: SO3.right_jacobian(g["v"]),
}


def check_message(op: str, dt, where: str, err: float) -> tuple[bool, str]:
    """``(passed, line)`` of one floor accuracy check (a NaN error fails)."""
    ok = bool(err <= TOL[dt])
    return ok, (
        f"floor check {op}, {np.dtype(dt).name}, {where}: max |floor − liekit| = {err:.2e} "
        f"(≤ {TOL[dt]:g}): " + ("ok" if ok else "FAILED, floor not timed")
    )


def edge_checks(lib) -> list[tuple[str, type, bool, str]]:
    """The angle-based floors against liekit on :func:`edge_inputs`:
    ``[(op, dtype, passed, line)]``."""
    res = []
    for dt in (np.float64, np.float32):
        g = edge_inputs(dt)
        for op, ref in EDGE_OPS.items():
            err = floor_error(op, floor_call(lib, op, g, len(g["v"]), dt)(), ref(g), dt)
            res.append((op, dt, *check_message(op, dt, "tiny and near-π angles", err)))
    return res


# ------------------------------------------- the Euler floors' accuracy


def _reference():
    """``(liekit_ref.reference, liekit_ref.metrics)``, the tests' mpmath
    reference, or ``(None, why)``."""
    if importlib.util.find_spec("mpmath") is None:
        return None, "mpmath is not installed (pip install -e '.[bench]')"
    tests = str(ROOT / "tests")
    if tests not in sys.path:
        sys.path.insert(0, tests)
    ref = importlib.import_module("liekit_ref.reference")
    return ref, importlib.import_module("liekit_ref.metrics")


def euler_inputs(quick: bool, seed: int = 11) -> dict:
    """Angles of the ``"xyz"`` sequence: random (middle angle in (−π/2, π/2))
    and near lock (the middle angle 1e-1 … 1e-7 rad from ±π/2, random outer
    angles): ``{family: (k, 3) float64 angles}``."""
    rng = np.random.default_rng(seed)
    m = 40 if quick else 500
    rand = np.stack(
        [rng.uniform(-np.pi, np.pi, m), rng.uniform(-1.5, 1.5, m), rng.uniform(-np.pi, np.pi, m)],
        axis=1,
    )
    d = np.repeat(10.0 ** -np.arange(1, 8), 4 if quick else 100)
    mid = rng.choice([-1.0, 1.0], len(d)) * (np.pi / 2 - d)
    near = np.stack(
        [rng.uniform(-np.pi, np.pi, len(d)), mid, rng.uniform(-np.pi, np.pi, len(d))], 1
    )
    return {"random": rand, "1e-1 … 1e-7 rad from lock": near}


def _euler_impls(lib, op: str, x, dt) -> dict:
    """``{name: callable}`` of the plain floor, the matched floor and liekit
    for ``op`` ("as_euler": ``x`` quaternions; "from_euler": angles), sequence
    ``"xyz"``; the floors only with a compiled ``lib``, the matched one only
    where ``MATCHED`` has it."""
    row, key = ("SO3 as_euler", "a") if op == "as_euler" else ("SO3 from_euler", "e")
    impls = {}
    if lib is not None:
        impls["plain floor"] = floor_call(lib, row, {key: x}, len(x), dt)
        if dt in MATCHED[row]:
            impls["matched floor"] = floor_call(lib, row, {key: x}, len(x), dt, matched=True)
    if op == "as_euler":
        impls["liekit"] = lambda: SO3.from_quat(x).as_euler("xyz")
    else:
        impls["liekit"] = lambda: SO3.from_euler("xyz", x).params
    return impls


def euler_accuracy(lib, quick: bool) -> list[str]:
    """Max error (eps) against mpmath of the plain floor, the accuracy-matched
    floor and liekit on :func:`euler_inputs`, float64 and float32: as_euler's
    backward error (the angle between the input rotation and the exact
    rotation of the returned angles) and its round trip (the same angle for
    liekit's ``from_euler`` of the returned angles), from_euler's relative
    error (the quaternion, up to sign)."""
    ref, metrics = _reference()
    if ref is None:
        return [f"not measured: {metrics}"]
    out = [
        "| operation | dtype | inputs | plain floor | matched floor | liekit |",
        "|---|---|---|---:|---:|---:|",
    ]

    def cells(impls: dict, measure) -> str:
        # the measure of each implementation's output, "–" for a missing one
        names = ("plain floor", "matched floor", "liekit")
        return " | ".join(measure(impls[k]()) if k in impls else "–" for k in names)

    for dt in (np.float64, np.float32):
        eps = float(np.finfo(dt).eps)
        name = np.dtype(dt).name
        for fam, ang in euler_inputs(quick).items():
            # as_euler of the exact rotations of the angles, rounded to dt
            q = np.array([[float(v) for v in ref.euler_quat("xyz", a)] for a in ang], dt)

            def backward_and_trip(got, q=q, dt=dt, eps=eps):
                got = np.asarray(got, np.float64).astype(dt)
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")  # gimbal-lock warnings
                    back = SO3.from_euler("xyz", got).params
                e = [
                    (ref.rot_angle(qi, ref.euler_quat("xyz", gi)), ref.rot_angle(qi, bi))
                    for qi, gi, bi in zip(q, got, back, strict=True)
                ]
                return " / ".join(f"{float(max(v)) / eps:.2f}" for v in zip(*e, strict=True))

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # gimbal-lock warnings
                row = cells(_euler_impls(lib, "as_euler", q, dt), backward_and_trip)
            out.append(f"| as_euler (backward / round trip) | {name} | {fam} | {row} |")
            # from_euler of the angles rounded to dt
            a = ang.astype(dt)
            exact = [ref.euler_quat("xyz", ai) for ai in a]

            def rel(got, exact=exact, eps=eps):
                pairs = zip(np.asarray(got, np.float64), exact, strict=True)
                return f"{max(metrics.err_quat(g, r, eps) for g, r in pairs):.2f}"

            row = cells(_euler_impls(lib, "from_euler", a, dt), rel)
            out.append(f"| from_euler | {name} | {fam} | {row} |")
    return out


# ------------------------------------------------------------- the run


def fmt(t: float | None, n: int) -> str:
    return "–" if t is None else f"{t / n * 1e9:.2f}"


def ratio(a: float | None, b: float | None) -> str:
    return "–" if a is None or b is None else f"{a / b:.2f}×"


def timed_together(calls: dict, n: int, budget: float, rounds: int) -> dict:
    """Seconds per call of each of ``calls`` (``{key: callable}``): the
    smallest of ``rounds`` medians (``run.median_time``, ``budget / rounds``
    each), the callables taking turns round by round, so that a slow spell of
    the shared machine falls on every column of a row, not on one."""
    best: dict = {}
    for _ in range(rounds):
        for key, fn in calls.items():
            t = run.median_time(fn, n, budget / rounds)
            best[key] = min(best.get(key, t), t)
    return best


def matched_table(rows: list[dict], n: int) -> list[str]:
    """The rows that have an accuracy-matched floor (``MATCHED``): liekit
    beside its plain and its matched floor."""
    out = [
        "",
        f"Accuracy-matched floors, N = {n:,} (ns per element; the errors of each floor are "
        "under *Euler floors' accuracy* below):",
        "",
        "| operation | dtype | liekit | plain floor | liekit / plain floor | matched floor "
        "| liekit / matched floor |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        for dt, sfx in ((np.float64, ""), (np.float32, "32")):
            if dt not in MATCHED.get(r["op"], {}):
                continue
            t, plain, m = r["liekit" + sfx], r["floor" + sfx], r["mfloor" + sfx]
            cells = [np.dtype(dt).name, fmt(t, n), fmt(plain, n), ratio(t, plain)]
            cells += [fmt(m, n), ratio(t, m)]
            out.append(f"| {r['op']} | " + " | ".join(cells) + " |")
    return out


def bench(sizes, budget: float, quick: bool) -> list[str]:
    lines: list[str] = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    liekit.set_num_threads(1)
    load_before = os.getloadavg()
    out(f"machine: {run.machine()}")
    out(
        "threads: liekit.get_num_threads() = "
        f"{liekit.get_num_threads()}; "
        + "; ".join(f"{k}={os.environ.get(k)!r}" for k in THREAD_ENV)
    )
    out("load average before (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in load_before))
    missing = [n for n, m in (("scipy", run.Rotation), ("numpy-quaternion", run.npq)) if m is None]
    if missing:
        out(f"peers not installed (skipped): {', '.join(missing)}")

    tmpdir = tempfile.TemporaryDirectory(prefix="liekit-floors-")
    lib, how = compile_floors(Path(tmpdir.name))
    if lib is None:
        out(f"floors: not built ({how}); floor columns left empty")
    else:
        out(f"floors: {how}")
        out(f"floors' vector math (nm -D): {vector_math(Path(tmpdir.name) / 'floors.so')}")
    bw = None
    if max(sizes) >= 100_000:
        bw = run.copy_bandwidth(1 << 27)
        out(f"copy bandwidth measured now (one thread): {bw / 1e9:.1f} GB/s (read + write)")

    checks: list[str] = []
    bad: set = set()  # (op, dtype) of floors that failed a check
    if lib is not None:
        for op, dt, ok, msg in edge_checks(lib):
            print(msg, flush=True)
            checks.append(msg)
            if not ok:
                bad.add((op, dt))
        one = floor_call(lib, "SO3 inverse", run.group_inputs(2, np.float64), 2, np.float64)
        t1 = run.median_time(one, 1, 0.05)
        msg = (
            f"floor call overhead (np.empty + ctypes, a call on 2 elements): {t1 * 1e6:.2f} µs "
            f"({t1 / 1000 * 1e9:.2f} ns per element at N = 1e3)"
        )
        out(msg)
    tables: list[str] = []
    for n in sizes:
        rows = []
        c64, c32 = run.make_cases(n, np.float64), run.make_cases(n, np.float32)
        in64, in32 = run.group_inputs(n, np.float64), run.group_inputs(n, np.float32)
        for op, impls in c64.items():
            r: dict = {"op": op}
            # every callable of the row, timed together below
            calls = {"liekit": impls["liekit"], "liekit32": c32[op]["liekit"]}
            calls |= {("peer", p): impls[p] for p in PEERS if p in impls}
            for dt, cases, inputs, key in (
                (np.float64, c64, in64, "floor"),
                (np.float32, c32, in32, "floor32"),
            ):
                r[key] = r["m" + key] = None
                if lib is None or op not in FLOORS:
                    continue
                # the plain floor, and the accuracy-matched one where there is one
                for matched in [False] + [True] * (dt in MATCHED.get(op, {})):
                    call = floor_call(lib, op, inputs, n, dt, matched=matched)
                    err = floor_error(op, call(), cases[op]["liekit"](), dt)
                    where = f"N = {n:,}" + (", accuracy-matched floor" if matched else "")
                    ok, msg = check_message(op, dt, where, err)
                    print(msg, flush=True)
                    checks.append(msg)
                    if ok and (op, dt) not in bad:
                        calls["m" + key if matched else key] = call
            times = timed_together(calls, n, budget, 1 if quick else ROUNDS)
            peers = [(k[1], t) for k, t in times.items() if isinstance(k, tuple)]
            r["peer"] = min(peers, key=lambda pt: pt[1]) if peers else None
            r |= {k: t for k, t in times.items() if not isinstance(k, tuple)}
            rows.append(r)
        show_bw = bw is not None and n >= 100_000
        tables.append("")
        tables.append(
            f"### N = {n:,} (ns per element, best of {1 if quick else ROUNDS} medians, one "
            "thread; ratios > 1: liekit is faster "
            "than the peer, slower than the floor)"
        )
        tables.append("")
        tables.append(
            "| operation | liekit f64 | best peer f64 | peer / liekit | C floor f64 "
            "| liekit / floor | copy floor | liekit / copy | liekit f32 | C floor f32 "
            "| liekit / floor f32 | f64 / f32 |"
        )
        tables.append("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            op, t, t32 = r["op"], r["liekit"], r["liekit32"]
            peer = r["peer"]
            copy = copy32 = None
            if show_bw and op in run.TRAFFIC:
                copy = run.TRAFFIC[op] / bw * n
                copy32 = copy / 2
            cells = [
                fmt(t, n),
                "–" if peer is None else f"{fmt(peer[1], n)} ({peer[0]})",
                "–" if peer is None else ratio(peer[1], t),
                fmt(r["floor"], n),
                ratio(t, r["floor"]),
                "–" if copy is None else f"{fmt(copy, n)} ({fmt(copy32, n)} f32)",
                "–" if copy is None else f"{ratio(t, copy)} ({ratio(t32, copy32)} f32)",
                fmt(t32, n),
                fmt(r["floor32"], n),
                ratio(t32, r["floor32"]),
                ratio(t, t32),
            ]
            tables.append(f"| {op} | " + " | ".join(cells) + " |")
        tables += matched_table(rows, n)
    for s in tables:
        out(s)
    out()
    out(
        'Euler floors\' accuracy (max error in eps against mpmath, sequence "xyz"; as_euler: '
        "the angle between the input rotation and the exact rotation of the returned angles, "
        "the accuracy report's measure, bound 4 eps, 3.5 for the round trip; from_euler: the "
        "quaternion's relative error):"
    )
    out()
    for s in euler_accuracy(lib, quick):
        out(s)
    out()
    out("Floor accuracy checks (before timing; quaternions compared up to sign):")
    out()
    for s in checks:
        out(f"- {s}")
    load_after = os.getloadavg()
    out()
    out("load average after (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in load_after))
    tmpdir.cleanup()
    return lines


HOW_TO_READ = """\
## How to read

* Every time is ns per element of one call on N elements, all on one
  thread: liekit with `set_num_threads(1)`, the peers with BLAS / OpenMP /
  MKL / XLA pinned to one thread before NumPy was imported. It is the
  per-core cost; `docs/benchmarks.md` has the default-thread run. A row's
  callables (liekit, the peers, the floors) take turns in three rounds,
  each a median over a third of the time budget, and each keeps its best
  round: a slow spell of the shared machine then falls on every column of
  the row, and a ratio compares like with like.
* **best peer** is the fastest of scipy, numpy-quaternion and the plain NumPy
  formula of `bench/run.py` (`liekit.scipy` is liekit itself and is left out);
  peer / liekit > 1 means liekit is faster.
* **C floor** is a plain fused loop of liekit's own formula in C
  (`bench/floors.c`, `cc -O3 -march=native -ffast-math`, sin / cos / atan2
  blocked so that gcc calls glibc's libmvec vector variants), with only the
  small-angle series the formula needs and no input checks, no rescaling, no
  non-finite handling. It allocates and writes a new array like liekit, and
  is called through ctypes (about a µs per call, 1 ns per element at
  N = 1e3). liekit / floor is what liekit's checks, special cases, accuracy
  measures (double-word Euler angles, rescaled norms) and dispatch cost over
  the formula alone: 1.0× means nothing. Before it was timed, each floor was
  compared with liekit's output on the same input (list above); a floor that
  failed would show `–`.
* **Accuracy-matched floors** (the Euler rows): the plain floors skip what
  keeps liekit's Euler angles accurate, so beside them the benchmark times a
  floor that adds exactly that (`bench/floors.c`: float64 `as_euler` with
  liekit's double-word `atan2` arguments; float32 `as_euler` and
  `from_euler` with liekit's float32 formulas evaluated in double), and
  measures every floor's error against mpmath (*Euler floors' accuracy*:
  random rotations and 1e-1 … 1e-7 rad from gimbal lock). A floor above the
  bounds (4 eps; 3.5 for the round trip) computes a less accurate answer than
  liekit must, so liekit / that floor is not a like-for-like ratio. float64
  `from_euler` has none: liekit's double-word sums are within 1.5× of the
  plain floor already.
* `from_quat+as_matrix`'s floor is fused (normalize and build the matrix in
  one pass, one output); liekit's row makes the intermediate rotation.
* **copy floor** (N = 1e6, the memory-bound operations of `run.TRAFFIC`):
  bytes read + written per element at the copy bandwidth measured in this
  run; below it only by caching. At N = 1e3 everything is in cache, so there
  is none.
* **f64 / f32** > 1: liekit's float32 is faster.
* The machine is shared: the load averages before and after say how quiet it
  was. Read the ratios, not the absolute times.
"""


def main(argv=None) -> list[str]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 1e3 only, short budget (smoke)")
    ap.add_argument(
        "--no-write", action="store_true", help="do not write docs/percore.md (--quick never does)"
    )
    args = ap.parse_args(argv)
    sizes = [1000] if args.quick else SIZES
    budget = 0.002 if args.quick else 0.3
    lines = bench(sizes, budget, args.quick)
    print()
    print(HOW_TO_READ)
    if not args.no_write and not args.quick:
        text = (
            "# Per-core benchmark\n\n"
            "Generated by `python3 bench/percore.py`: every operation of `bench/run.py` on one "
            "thread, beside a plain C floor of the same formula (`bench/floors.c`). Every "
            "number below comes from one run.\n\n" + "\n".join(lines) + "\n\n" + HOW_TO_READ
        )
        (ROOT / "docs" / "percore.md").write_text(text)
    return lines


if __name__ == "__main__":
    main()
