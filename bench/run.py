"""liekit beside its peers, in one process, side by side.

Run:  python3 -m pip install ".[bench]" && python3 bench/run.py
      (``--quick`` for a smoke run; ``--no-write`` to leave docs/benchmarks.md alone)

For each operation and batch size N ∈ {1, 1e3, 1e6} it times liekit (float64,
and float32), scipy's ``Rotation`` / ``RigidTransform``, the same scipy calls on
``liekit.scipy`` (the drop-in; its ratio is scipy's time over its own),
numpy-quaternion and a plain vectorized NumPy formula, all in this process, and
prints medians: µs per call at N = 1, ns per element otherwise, with the ratio
peer / liekit (> 1: liekit is faster). At N = 1e6 it also prints

* the memory-traffic floor of the memory-bound operations (bytes read + written
  at the copy bandwidth measured in this run) and liekit's ratio to it, with a
  fresh output and with ``out=`` (no first-touch page faults);
* liekit's speed-up from threads (default threads vs ``set_num_threads(1)``);
* float32 vs float64;
* the peak memory of ``SO3.exp`` of 1e7 rotation vectors (tracemalloc) against
  input + output bytes;
* two Python threads calling liekit at once (the GIL is released in kernels).

Peers are optional: a missing one is reported and skipped. Timings are never
asserted anywhere; the machine is shared, so read the ratios.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import threading
import time
import tracemalloc
from pathlib import Path

import numpy as np

import liekit
import liekit.scipy as lks
from liekit import SE3, SO3

try:
    from scipy.spatial.transform import Rotation
except ImportError:  # optional peer
    Rotation = None
try:
    from scipy.spatial.transform import RigidTransform
except ImportError:  # scipy < 1.16
    RigidTransform = None
try:
    import quaternion as npq
except ImportError:  # optional peer
    npq = None

ROOT = Path(__file__).resolve().parent.parent


def _load_geometry():
    """``bench/geometry.py`` (the geometry rows), loaded by path so this file
    runs as a script and as a module loaded from its path alike."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_geometry", ROOT / "bench" / "geometry.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


geometry = _load_geometry()


# ----------------------------------------------------------------- timing


def median_time(fn, n_elem: int, budget: float) -> float:
    """Median seconds per call of ``fn`` over repeats filling ~``budget`` s."""
    fn()  # warm up (and first-touch of caches)
    t0 = time.perf_counter()
    fn()
    one = max(time.perf_counter() - t0, 1e-7)
    number = max(1, int(0.2 * budget / one / 5)) if one < budget / 25 else 1
    repeat = max(2, min(15, int(budget / max(one * number, 1e-9))))
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        runs.append((time.perf_counter() - t0) / number)
    return statistics.median(runs)


# ------------------------------------------------------ NumPy formulas (peer)


def np_qmul(a, b):
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def np_exp(v):
    th = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(th > 1e-8, np.sin(th / 2) / th, 0.5)
    return np.concatenate([k * v, np.cos(th / 2)], axis=-1)


def np_log(q):
    v, w = q[..., :3], q[..., 3:]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    s = np.where(w < 0, -1.0, 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(n > 1e-12, 2 * np.arctan2(n, np.abs(w)) / n, 2.0)
    return s * f * v


def np_rotate(q, p):
    u, w = q[..., :3], q[..., 3:]
    t = 2 * np.cross(u, p)
    return p + w * t + np.cross(u, t)


def np_matrix(q):
    x, y, z, w = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            1 - 2 * (y * y + z * z),
            2 * (x * y - z * w),
            2 * (x * z + y * w),
            2 * (x * y + z * w),
            1 - 2 * (x * x + z * z),
            2 * (y * z - x * w),
            2 * (x * z - y * w),
            2 * (y * z + x * w),
            1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(q.shape[:-1] + (3, 3))


def np_from_matrix(m):
    # trace-based (the common, not the robust, formula)
    w = 0.5 * np.sqrt(np.maximum(1 + m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2], 1e-300))
    x = (m[..., 2, 1] - m[..., 1, 2]) / (4 * w)
    y = (m[..., 0, 2] - m[..., 2, 0]) / (4 * w)
    z = (m[..., 1, 0] - m[..., 0, 1]) / (4 * w)
    return np.stack([x, y, z, w], axis=-1)


def np_from_euler_xyz(e):
    h = e / 2
    c, s = np.cos(h), np.sin(h)
    qx = np.stack([s[..., 0], 0 * s[..., 0], 0 * s[..., 0], c[..., 0]], axis=-1)
    qy = np.stack([0 * s[..., 1], s[..., 1], 0 * s[..., 1], c[..., 1]], axis=-1)
    qz = np.stack([0 * s[..., 2], 0 * s[..., 2], s[..., 2], c[..., 2]], axis=-1)
    return np_qmul(qz, np_qmul(qy, qx))


def np_se3_compose(a, b):
    q = np_qmul(a[..., :4], b[..., :4])
    t = a[..., 4:] + np_rotate(a[..., :4], b[..., 4:])
    return np.concatenate([q, t], axis=-1)


def np_se3_act(a, p):
    return np_rotate(a[..., :4], p) + a[..., 4:]


def np_se3_exp(tau):
    rho, phi = tau[..., :3], tau[..., 3:]
    th = np.linalg.norm(phi, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(th > 1e-4, (1 - np.cos(th)) / th**2, 0.5)
        c = np.where(th > 1e-4, (th - np.sin(th)) / th**3, 1 / 6)
    u = np.cross(phi, rho)
    t = rho + b * u + c * np.cross(phi, u)
    return np.concatenate([np_exp(phi), t], axis=-1)


def np_right_jacobian(w):
    th = np.linalg.norm(w, axis=-1)[..., None, None]
    k = np.zeros(w.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(th > 1e-4, (1 - np.cos(th)) / th**2, 0.5)
        c = np.where(th > 1e-4, (th - np.sin(th)) / th**3, 1 / 6)
    return np.eye(3) - b * k + c * (k @ k)


# ------------------------------------------------------------ the cases


def make_cases(n: int, dt):
    """{op: {implementation: zero-argument callable}} for batch size n: the
    group operations, then the geometry rows (``bench/geometry.py``)."""
    cases = _group_cases(n, dt)
    cases.update(geometry.cases(n, dt))
    return cases


def group_inputs(n: int, dt) -> dict:
    """The inputs of the group operations' rows of :func:`make_cases` (the same
    arrays and objects its callables use), by name: ``v`` rotation vectors,
    ``q``, ``q2`` unit quaternions, ``p`` points, ``e`` Euler angles, ``tau``
    SE3 tangents, ``a``, ``b``, ``a1`` rotations, ``m`` matrices of ``a``,
    ``ta``, ``tb`` rigid transforms."""
    rng = np.random.default_rng(0)
    shape = () if n == 1 else (n,)
    v = (rng.normal(size=shape + (3,)) * 0.8).astype(dt)
    q = rng.normal(size=shape + (4,))
    q = (q / np.linalg.norm(q, axis=-1, keepdims=True)).astype(dt)
    q2 = rng.normal(size=shape + (4,))
    q2 = (q2 / np.linalg.norm(q2, axis=-1, keepdims=True)).astype(dt)
    p = rng.normal(size=shape + (3,)).astype(dt)
    e = rng.uniform(-1.5, 1.5, size=shape + (3,)).astype(dt)
    tau = rng.normal(size=shape + (6,)).astype(dt)
    a, b = SO3.from_quat(q), SO3.from_quat(q2)
    a1 = SO3.from_quat(q.reshape(-1, 4)[0])
    m = a.as_matrix()
    ta, tb = SE3.exp(tau), SE3.exp(tau[..., ::-1].copy())
    return dict(v=v, q=q, q2=q2, p=p, e=e, tau=tau, a=a, b=b, a1=a1, m=m, ta=ta, tb=tb)


def _group_cases(n: int, dt):
    """The group operations' rows of :func:`make_cases`."""
    g = group_inputs(n, dt)
    v, q, q2, p, e, tau = g["v"], g["q"], g["q2"], g["p"], g["e"], g["tau"]
    a, b, a1, m, ta, tb = g["a"], g["b"], g["a1"], g["m"], g["ta"], g["tb"]
    cases = {
        "SO3 exp": {"liekit": lambda: SO3.exp(v)},
        "SO3 log": {"liekit": lambda: a.log()},
        "SO3 compose": {"liekit": lambda: a @ b},
        "SO3 inverse": {"liekit": lambda: a.inverse()},
        "SO3 act N×N": {"liekit": lambda: a.act(p)},
        "SO3 act 1×N": {"liekit": lambda: a1.act(p)},
        "from_quat+as_matrix": {"liekit": lambda: SO3.from_quat(q).as_matrix()},
        "SO3 from_matrix": {"liekit": lambda: SO3.from_matrix(m)},
        "SO3 from_euler": {"liekit": lambda: SO3.from_euler("xyz", e)},
        "SO3 as_euler": {"liekit": lambda: a.as_euler("xyz")},
        "SE3 exp": {"liekit": lambda: SE3.exp(tau)},
        "SE3 log": {"liekit": lambda: ta.log()},
        "SE3 compose": {"liekit": lambda: ta @ tb},
        "SE3 act": {"liekit": lambda: ta.act(p)},
        "SO3 right_jacobian": {"liekit": lambda: SO3.right_jacobian(v)},
    }
    if dt != np.float64:
        return cases
    qn, q2n, pn, vn, en, mn, taun = q, q2, p, v, e, m, tau
    np_cases = {
        "SO3 exp": lambda: np_exp(vn),
        "SO3 log": lambda: np_log(qn),
        "SO3 compose": lambda: np_qmul(qn, q2n),
        "SO3 inverse": lambda: qn * np.array([-1.0, -1.0, -1.0, 1.0]),
        "SO3 act N×N": lambda: np_rotate(qn, pn),
        "SO3 act 1×N": lambda: pn @ np_matrix(qn.reshape(-1, 4)[0]).T,
        "from_quat+as_matrix": lambda: np_matrix(qn / np.linalg.norm(qn, axis=-1, keepdims=True)),
        "SO3 from_matrix": lambda: np_from_matrix(mn),
        "SO3 from_euler": lambda: np_from_euler_xyz(en),
        "SE3 exp": lambda: np_se3_exp(taun),
        "SE3 compose": lambda: np_se3_compose(ta.params, tb.params),
        "SE3 act": lambda: np_se3_act(ta.params, pn),
        "SO3 right_jacobian": lambda: np_right_jacobian(vn),
    }
    for k, f in np_cases.items():
        cases[k]["numpy"] = f
    if Rotation is not None:
        for k, f in scipy_cases(Rotation, RigidTransform, q, q2, v, p, m, e, tau).items():
            cases[k]["scipy"] = f
    for k, f in scipy_cases(lks.Rotation, lks.RigidTransform, q, q2, v, p, m, e, tau).items():
        cases[k]["liekit.scipy"] = f
    if npq is not None:
        qa = npq.from_float_array(q[..., [3, 0, 1, 2]])
        qb = npq.from_float_array(q2[..., [3, 0, 1, 2]])
        qa1 = npq.from_float_array(q.reshape(-1, 4)[0, [3, 0, 1, 2]])
        nc = {
            "SO3 exp": lambda: npq.from_rotation_vector(v),
            "SO3 log": lambda: npq.as_rotation_vector(qa),
            "SO3 compose": lambda: qa * qb,
            "SO3 inverse": lambda: np.conjugate(qa),
            "SO3 act 1×N": lambda: npq.rotate_vectors(qa1, p),
            "from_quat+as_matrix": lambda: npq.as_rotation_matrix(
                npq.from_float_array(q[..., [3, 0, 1, 2]])
            ),
            "SO3 from_matrix": lambda: npq.from_rotation_matrix(m),
        }
        for k, f in nc.items():
            cases[k]["numpy-quaternion"] = f
    return cases


def scipy_cases(Rotation, RigidTransform, q, q2, v, p, m, e, tau) -> dict:
    """The rows of scipy's ``Rotation`` / ``RigidTransform`` API, written once
    and run on scipy's classes and on ``liekit.scipy``'s (the drop-in): the
    same user code on both."""
    ra, rb = Rotation.from_quat(q), Rotation.from_quat(q2)
    ra1 = Rotation.from_quat(q.reshape(-1, 4)[0])
    sc = {
        "SO3 exp": lambda: Rotation.from_rotvec(v),
        "SO3 log": lambda: ra.as_rotvec(),
        "SO3 compose": lambda: ra * rb,
        "SO3 inverse": lambda: ra.inv(),
        "SO3 act N×N": lambda: ra.apply(p),
        "SO3 act 1×N": lambda: ra1.apply(p),
        "from_quat+as_matrix": lambda: Rotation.from_quat(q).as_matrix(),
        "SO3 from_matrix": lambda: Rotation.from_matrix(m),
        "SO3 from_euler": lambda: Rotation.from_euler("xyz", e),
        "SO3 as_euler": lambda: ra.as_euler("xyz"),
    }
    if RigidTransform is not None:
        exp_coords = np.concatenate([tau[..., 3:], tau[..., :3]], axis=-1)
        rta = RigidTransform.from_exp_coords(exp_coords)
        rtb = RigidTransform.from_exp_coords(exp_coords[..., ::-1].copy())
        sc["SE3 exp"] = lambda: RigidTransform.from_exp_coords(exp_coords)
        sc["SE3 log"] = lambda: rta.as_exp_coords()
        sc["SE3 compose"] = lambda: rta * rtb
        sc["SE3 act"] = lambda: rta.apply(p)
    return sc


# bytes read + written per element of the memory-bound operations (float64)
TRAFFIC = {
    "SO3 compose": (4 + 4 + 4) * 8,
    "SO3 inverse": (4 + 4) * 8,
    "from_quat+as_matrix": (4 + 4 + 4 + 9) * 8,  # from_quat reads 4, writes 4; as_matrix 4 → 9
    "SO3 act 1×N": (3 + 3) * 8,
}
COMPUTE_BOUND = ["SO3 exp", "SO3 log", "SO3 from_euler", "SO3 as_euler", "SO3 from_matrix"]


def copy_bandwidth(nbytes: int = 1 << 27) -> float:
    """Bytes per second of a large array copy (read + write counted)."""
    src = np.ones(nbytes // 8)
    dst = np.empty_like(src)
    np.copyto(dst, src)
    t = min(_timed(lambda: np.copyto(dst, src)) for _ in range(7))
    return 2 * nbytes / t


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    vers = [f"liekit {liekit.__version__}", f"numpy {np.__version__}"]
    if Rotation is not None:
        import scipy

        vers.append(f"scipy {scipy.__version__}")
    if npq is not None:
        vers.append(f"numpy-quaternion {getattr(npq, '__version__', '?')}")
    return (
        f"{cpu}, {os.cpu_count()} logical cores, {platform.system()} {platform.release()}, "
        f"Python {platform.python_version()}; " + ", ".join(vers)
    )


def fmt_time(t: float, n: int) -> str:
    return f"{t * 1e6:.3f} µs" if n == 1 else f"{t / n * 1e9:.2f} ns"


def run(sizes, budget: float, quick: bool):
    lines = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    peers = ["scipy", "liekit.scipy", "numpy-quaternion", "numpy"]
    out(f"machine: {machine()}")
    out(f"liekit threads: {liekit.get_num_threads()}")
    missing = [n for n, m in (("scipy", Rotation), ("numpy-quaternion", npq)) if m is None]
    if missing:
        out(f"peers not installed (skipped): {', '.join(missing)}")
    results = {}
    for n in sizes:
        unit = "µs per call" if n == 1 else "ns per element"
        out()
        out(
            f"### N = {n:,} ({unit}, median; ratio = peer / liekit float64; "
            "liekit.scipy column: scipy / liekit.scipy)"
        )
        out()
        out("| operation | liekit f64 | liekit f32 | " + " | ".join(peers) + " |")
        out("|---|---:|---:|" + "---:|" * len(peers))
        c64, c32 = make_cases(n, np.float64), make_cases(n, np.float32)
        for op, impls in c64.items():
            t = median_time(impls["liekit"], n, budget)
            t32 = median_time(c32[op]["liekit"], n, budget)
            results[(op, n)] = {"liekit": t, "liekit32": t32}
            cells = [fmt_time(t, n), fmt_time(t32, n)]
            for peer in peers:
                if peer in impls:
                    tp = median_time(impls[peer], n, budget)
                    results[(op, n)][peer] = tp
                    if peer == "liekit.scipy":  # the drop-in: scipy's time over its own
                        ts = results[(op, n)].get("scipy")
                        ratio = f" ({ts / tp:.1f}×)" if ts is not None else ""
                    else:
                        ratio = f" ({tp / t:.1f}×)"
                    cells.append(f"{fmt_time(tp, n)}{ratio}")
                else:
                    cells.append("–")
            out(f"| {op} | " + " | ".join(cells) + " |")
    slow = [
        f"{op} at N = {n:,}"
        for (op, n), r in results.items()
        if "liekit.scipy" in r and "scipy" in r and r["liekit.scipy"] >= r["scipy"]
    ]
    out()
    out("liekit.scipy (the drop-in) not faster than scipy on: " + (", ".join(slow) or "no row"))
    big = max(sizes)
    if quick or big >= 100_000:
        out()
        out(f"### Memory-bound operations at N = {big:,}: against the traffic floor")
        bw = copy_bandwidth(1 << 22 if quick else 1 << 28)
        out()
        out(f"copy bandwidth measured now: {bw / 1e9:.1f} GB/s (read + write)")
        out()
        out("| operation | bytes/element | floor ns | liekit ns | ratio | with out= ns | ratio |")
        out("|---|---:|---:|---:|---:|---:|---:|")
        rng = np.random.default_rng(1)
        q = rng.normal(size=(big, 4))
        a = SO3.from_quat(q)
        b = SO3.from_quat(rng.normal(size=(big, 4)))
        a1 = SO3.from_quat(q[0])
        p = rng.normal(size=(big, 3))
        buf3, buf9 = np.empty((big, 3)), np.empty((big, 3, 3))
        with_out = {
            "from_quat+as_matrix": lambda: SO3.from_quat(q).as_matrix(out=buf9),
            "SO3 act 1×N": lambda: a1.act(p, out=buf3),
        }
        for op, nbytes in TRAFFIC.items():
            floor = nbytes / bw * 1e9
            t = results[(op, big)]["liekit"] / big * 1e9
            row = f"| {op} | {nbytes} | {floor:.2f} | {t:.2f} | {t / floor:.2f}× |"
            if op in with_out:
                to = median_time(with_out[op], big, budget) / big * 1e9
                row += f" {to:.2f} | {to / floor:.2f}× |"
            else:
                row += " – | – |"
            out(row)
        del a, b, buf9
        out()
        out(f"### Threads at N = {big:,}: liekit default threads vs one thread (float64)")
        out()
        out("| operation | 1 thread ns | default ns | speed-up |")
        out("|---|---:|---:|---:|")
        cases = make_cases(big, np.float64)
        default = liekit.get_num_threads()
        for op in COMPUTE_BOUND:
            liekit.set_num_threads(1)
            t1 = median_time(cases[op]["liekit"], big, budget)
            liekit.set_num_threads(default)
            tn = results[(op, big)]["liekit"]
            out(f"| {op} | {t1 / big * 1e9:.2f} | {tn / big * 1e9:.2f} | {t1 / tn:.2f}× |")
        out()
        out(f"### float32 vs float64 at N = {big:,} (liekit; ratio > 1: float32 faster)")
        out()
        out("| operation | f64 ns | f32 ns | f64 / f32 |")
        out("|---|---:|---:|---:|")
        for op in c64:
            r = results[(op, big)]
            out(
                f"| {op} | {r['liekit'] / big * 1e9:.2f} | {r['liekit32'] / big * 1e9:.2f} "
                f"| {r['liekit'] / r['liekit32']:.2f} |"
            )
        del cases
        out()
        out("### Peak memory and Python threads")
        out()
        n_mem = 100_000 if quick else 10_000_000
        v = np.random.default_rng(2).normal(size=(n_mem, 3))
        tracemalloc.start()
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        r = SO3.exp(v)
        peak = tracemalloc.get_traced_memory()[1] - base
        tracemalloc.stop()
        io = v.nbytes + r.params.nbytes
        out(
            f"SO3.exp of {n_mem:,} rotation vectors: peak {peak / 1e6:.0f} MB allocated during "
            f"the call (output {r.params.nbytes / 1e6:.0f} MB; input {v.nbytes / 1e6:.0f} MB "
            f"already allocated); (input + peak) / (input + output) = {(v.nbytes + peak) / io:.3f}"
        )
        del r
        liekit.set_num_threads(1)
        chunks = np.array_split(v[: big * 2], 4)
        seq = median_time(lambda: [SO3.exp(c) for c in chunks], 1, budget)

        def two_threads():
            ts = [
                threading.Thread(target=lambda cs=cs: [SO3.exp(c) for c in cs])
                for cs in (chunks[:2], chunks[2:])
            ]
            for th in ts:
                th.start()
            for th in ts:
                th.join()

        par = median_time(two_threads, 1, budget)
        liekit.set_num_threads(default)
        out(
            f"two Python threads, each SO3.exp of 2 × {len(chunks[0]):,} (liekit threads = 1): "
            f"{seq * 1e3:.1f} ms sequential, {par * 1e3:.1f} ms in two threads: "
            f"{seq / par:.2f}× (the GIL is released inside kernels)"
        )
    return lines


def main(argv=None) -> list[str]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, short budget (smoke)")
    ap.add_argument("--no-write", action="store_true", help="do not write docs/benchmarks.md")
    args = ap.parse_args(argv)
    sizes = [1, 1000, 10_000] if args.quick else [1, 1000, 1_000_000]
    budget = 0.002 if args.quick else 0.6
    lines = run(sizes, budget, args.quick)
    if not args.no_write and not args.quick:
        text = (
            "# Benchmarks\n\n"
            'Generated by `python3 bench/run.py` (after `python3 -m pip install ".[bench]"`);'
            " every number below comes from one run, with all libraries in one process.\n"
            "Ratios are peer time / liekit time (> 1: liekit is faster). The machine is "
            "shared and noisy: read the ratios, not the absolute times. Notes on what "
            "each optimization was expected to gain and gained: `bench/NOTES.md`.\n\n"
            + "\n".join(lines)
            + "\n"
        )
        (ROOT / "docs" / "benchmarks.md").write_text(text)
    return lines


if __name__ == "__main__":
    main()
